format: jb-book
root: book/intro
parts:
  - caption: Start here
    chapters:
      - file: book/design
  - caption: The paper, chapter by chapter
    numbered: true
    chapters:
      - file: book/twoports
      - file: book/device
      - file: book/impedance
      - file: book/admittance
      - file: book/duality
      - file: book/zwidth
  - caption: Beyond the paper
    numbered: true
    chapters:
      - file: book/sampled_data
      - file: book/toy
      - file: book/push
      - file: book/own_device
      - file: book/passivity_control
  - caption: Reference
    chapters:
      - file: book/errata
      - file: book/equation_index
      - file: book/api
        sections:
          - file: book/api_core
          - file: book/api_displays
          - file: book/api_sampled
          - file: book/api_sampled_search
          - file: book/api_general
          - file: book/api_toy
          - file: book/api_toy_runs
          - file: book/api_atlas
          - file: book/api_figures
          - file: book/api_cli
      - file: book/bibliography
      - file: book/reproducing

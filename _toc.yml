format: jb-book
root: book/intro
parts:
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
      - file: book/bibliography
      - file: book/reproducing

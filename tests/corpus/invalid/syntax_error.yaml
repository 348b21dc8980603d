machine:
  name: pc05
  gravity: [0, 0, -9.81
linkage:
  boom: {}

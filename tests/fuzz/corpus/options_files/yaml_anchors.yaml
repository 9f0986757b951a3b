
~~~~

~~~~
base: &b
  x: 1
  y: [1, 2, 3]
fluid:
  <<: *b
  z: "quoted value"

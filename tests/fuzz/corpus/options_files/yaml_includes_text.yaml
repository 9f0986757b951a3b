-max_steps 2

~~~~

~~~~
dem:
  radius: 0.001
$$a: !include a.opts

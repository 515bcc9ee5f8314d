# expect: params lists parameter names
tree: t
params: [{part: 1}]
root:
  success: {}

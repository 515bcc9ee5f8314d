# expect: outside the search path
tree: t
root:
  include: /proc/self/environ

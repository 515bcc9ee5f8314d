# expect: is not a regular file
tree: t
root:
  include: /dev/zero

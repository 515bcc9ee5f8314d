# expect: outside the search path
tree: t
root:
  include: ../../../../../../etc/passwd

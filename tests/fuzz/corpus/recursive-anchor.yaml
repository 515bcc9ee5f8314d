# expect: refers to the value that contains it
a: &a
  - *a

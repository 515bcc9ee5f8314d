# INSPECT_TYPE: which hotel type the type-specific parts on the hotel point to.
tree: inspect_type
inputs: [task]
root:
  sequence:
    children:
      - perceive: {observe: type}
      - report_outcome: {result: observation}

# INSPECT_INVENTORY: which containers on the inventory table hold their part.
tree: observe_inventory
inputs: [task]
root:
  sequence:
    children:
      - perceive: {observe: inventory}
      - report_outcome: {result: observation}

# PERCEIVE: which parts are on the hotel, seen by the workspace camera.
tree: observe_workspace
inputs: [task]
root:
  sequence:
    children:
      - perceive: {observe: workspace}
      - report_outcome: {result: observation}

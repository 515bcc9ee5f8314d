# The assistant: decide what to do next, do it, report how it went, repeat.
# The decision node plans while the last task's outcome updates its belief; the task
# switch runs the subtree of the chosen task. Edit freely: `agr validate` checks it and
# a running scenario picks up a valid edit at the next safe point.
tree: assist
doc: the paper's assistance loop (active goal recognition + fetching missing parts)
root:
  sequence:
    name: assist
    memory: false
    children:
      - agr_decision: {name: decide, planner: rage, simulations: 65536, time_limit: 1.0}
      - task_switch:
          name: do task
          observe_workspace: {include: tasks/observe_workspace.yaml}
          observe_inventory: {include: tasks/observe_inventory.yaml}
          inspect_type: {include: tasks/inspect_type.yaml}
          bring: {include: tasks/bring_part.yaml, with: {part: "{task.part}"}}

# BRING part: fetch the part's box from storage and put it on the inventory table.
# Fetching is retried (a slipped grasp or a blocked path re-plans from where the robot
# is); if it still fails, or the box cannot be delivered, the failure is reported so
# the planner knows the part did not arrive.
tree: bring_part
params: {part: "name of the part to bring"}
inputs: [task]
root:
  selector:
    name: bring or report failure
    children:
      - sequence:
          name: bring {part}
          children:
            - retry:
                attempts: 3
                child:
                  sequence:
                    name: fetch box
                    children:
                      - navigate: {to: storage, part: "{part}"}
                      - look_at: {target: box, part: "{part}"}
                      - find_box: {part: "{part}"}
                      - pick_box: {part: "{part}"}
            - retry:
                attempts: 2
                child:
                  sequence:
                    name: deliver box
                    children:
                      - navigate: {to: inventory, part: "{part}"}
                      - place_box: {part: "{part}"}
            - report_outcome: {result: delivered}
      - report_outcome: {result: not_delivered}

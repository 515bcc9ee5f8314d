# BRING part: fetch the part's box from storage and put it on the inventory table.
#
# Recovery, by the failure reason a skill reports:
# - no_path, planning_timeout, collision (navigate, pick at the rack): the fetch is
#   retried from where the robot is (navigate re-plans around a blocked path itself,
#   and fails with no_path only when no path is left).
# - target_missing at the rack (find_box saw another part, the fingers closed on
#   nothing): the fetch is retried, looking again.
# - grasp_slipped (the box fell while carrying it), or a box that came to rest off its
#   spot (place reports collision): the box is looked for with the robot's camera
#   (locate_box), picked up again from where it lies (the deck, where a box carried
#   low lands upright; the floor), and delivered; the delivery is tried up to five
#   times (every pick may slip again).
# - part_missing (place: the box is on its spot, but its part did not come with it, e.g.
#   it fell out on the way): not picked up again (the robot fetches boxes, not loose
#   parts), so the delivery fails at once and the box is reported lost, the part with it.
# - a box that cannot be found or picked up again is reported lost: the planner then
#   takes the part as unavailable.
# - a box still in the hand when the delivery gave up (its drop spot stayed taken or out
#   of reach five times) is put back on its place in storage, so the hand is free for
#   the next task, and the part reported not delivered (it can be brought later).
# - any other failure reports the part not delivered (its box is still in storage).
# - canceled comes only from above (a timeout, a reload): nothing to recover.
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
                attempts: 5
                child:
                  sequence:
                    name: deliver box
                    children:
                      - selector:
                          name: box in hand
                          children:
                            - holding: {part: "{part}"}
                            - sequence:
                                name: pick up the dropped box
                                children:
                                  - condition: {key: failure, op: ne, value: part_missing}
                                  - locate_box: {part: "{part}"}
                                  - navigate: {to: found_box, part: "{part}"}
                                  - pick_box: {part: "{part}"}
                      - navigate: {to: inventory, part: "{part}"}
                      - place_box: {part: "{part}"}
            - report_outcome: {result: delivered}
      - sequence:
          name: report a lost box
          children:
            - box_lost: {part: "{part}"}
            - report_outcome: {result: lost}
      - sequence:
          name: put the box back
          children:
            - holding: {part: "{part}"}
            - navigate: {to: storage, part: "{part}"}
            - place_box: {part: "{part}", to: storage}
            - report_outcome: {result: not_delivered}
      - report_outcome: {result: not_delivered}

"""The live viser dashboard of a run: 3D scene, behaviour tree, belief, planner, timeline.

Split by job so the logic is testable without a browser:

- :mod:`.state` folds the run's event stream into what the page should show (pure Python);
- :mod:`.timeline` turns worker and task events into the lanes of the scenario figure;
- :mod:`.inspector` judges decisions (warnings by the robot's own belief) and puts
  observations and task outcomes into words;
- :mod:`.tree_svg`, :mod:`.panels` render state as SVG/HTML strings (pure functions);
- :mod:`.urdf` reads the robot's URDF (links, visuals, joints) for the 3D view;
- :mod:`.scene` mirrors the world and the robot in viser's scene and moves poses;
- :mod:`.controls` maps the control widgets onto :class:`~agr.app.control.RunControl`;
- :mod:`.server` wires a viser server to an event bus on its own thread;
- :mod:`.replay` loads a finished run's ``events.jsonl`` (damaged lines skipped) and
  keeps snapshots for the time cursor.

The tests drive the real path: a short real scenario (``worlds/scenarios/quick.yaml``)
run once per test session, whose folder the state, replay and page tests read.
"""

"""The live viser dashboard of a run: 3D scene, behaviour tree, belief, planner, timeline.

Split by job so the logic is testable without a browser:

- :mod:`.state` folds the run's event stream into what the page should show (pure Python);
- :mod:`.timeline` turns worker and task events into the lanes of the scenario figure;
- :mod:`.tree_svg`, :mod:`.panels` render state as SVG/HTML strings (pure functions);
- :mod:`.urdf` reads the robot's URDF (links, visuals, joints) for the 3D view;
- :mod:`.scene` mirrors the world and the robot in viser's scene and moves poses;
- :mod:`.controls` maps the control widgets onto :class:`~agr.app.control.RunControl`;
- :mod:`.server` wires a viser server to an event bus on its own thread;
- :mod:`.replay` loads a finished run's ``events.jsonl`` for the time slider;
- :mod:`.synthetic` is a scripted event producer for tests and the demo (not the product).
"""

# A large hotel for the exact belief's tests (tests/native/test_exact_belief.py,
# tests/plugins/test_bayes_rage.py): 16 parts and 6 types, the most parts the exact
# belief holds. Every type is the four common parts p00-p03 plus four of the twelve
# others, and neighbouring types share two of those, so no mounted part but a few
# tells one type; only the hotel section (load_problem reads nothing else).
# The model is the workshop's (assist profile, timed, K-type rule).
hotel:
  parts:
    - {name: p00, colour: [0.90, 0.18, 0.18]}
    - {name: p01, colour: [0.90, 0.45, 0.18]}
    - {name: p02, colour: [0.90, 0.72, 0.18]}
    - {name: p03, colour: [0.81, 0.90, 0.18]}
    - {name: p04, colour: [0.54, 0.90, 0.18]}
    - {name: p05, colour: [0.27, 0.90, 0.18]}
    - {name: p06, colour: [0.18, 0.90, 0.36]}
    - {name: p07, colour: [0.18, 0.90, 0.63]}
    - {name: p08, colour: [0.18, 0.90, 0.90]}
    - {name: p09, colour: [0.18, 0.63, 0.90]}
    - {name: p10, colour: [0.18, 0.36, 0.90]}
    - {name: p11, colour: [0.27, 0.18, 0.90]}
    - {name: p12, colour: [0.54, 0.18, 0.90]}
    - {name: p13, colour: [0.81, 0.18, 0.90]}
    - {name: p14, colour: [0.90, 0.18, 0.72]}
    - {name: p15, colour: [0.90, 0.18, 0.45]}
  types:
    A: [p00, p01, p02, p03, p04, p05, p06, p07]
    B: [p00, p01, p02, p03, p06, p07, p08, p09]
    C: [p00, p01, p02, p03, p08, p09, p10, p11]
    D: [p00, p01, p02, p03, p10, p11, p12, p13]
    E: [p00, p01, p02, p03, p12, p13, p14, p15]
    F: [p00, p01, p02, p03, p14, p15, p04, p05]
  model:
    profile: assist
    rules: {consistent_types: true}
    accuracy: 0.95
    expertise: 0.9
    timing: {pace: 12.5, perceive: 2.1, inspect_type: 2.1, inspect_inventory: 2.1, bring: 49.0}
    bring_success: 1.0
    rewards: {perceive: -0.1, inspect_type: -0.1, inspect_type_ambiguous: -0.2, inspect_inventory: -0.1,
              bring_anticipated: 2.0, bring_unused: -10.0}

# The tiny test run (layered over config/test.yaml) with the paper's extension switched on: the
# full maneuver set (27 moves) at two altitude levels. For tests only: the levels are placeholders,
# not the levels of any study.
run: test-full
scenario:
  maneuvers: full
  altitudes_m: [100, 120]

# expect: not a regular file
obstacles:
  - mesh: ../../mesh/bad

# expect: a vertex is not finite
obstacles:
  - mesh: ../../mesh/bad/nan_vertex.obj

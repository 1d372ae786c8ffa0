# expect: cannot be read as a mesh
robot:
  urdf: ../../urdf/bad/garbage_mesh.urdf

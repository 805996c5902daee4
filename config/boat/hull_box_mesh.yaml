# A hull from a user's closed STL mesh: the 2 x 1 x 0.5 m test box, rigid density.
# Mesh files are relative to this file's folder. Keys: docs/sea_hull.md.
hull:
  shape: mesh
  voxel:
    cube_size_m: 0.1
  regions:
    - {name: rigid, density_kg_m3: 500.0}
  meshes:                        # later entries win where meshes overlap
    - {file: meshes/box_2x1x05.stl, region: rigid, scale: 1.0, offset_m: [0.0, 0.0, 0.0]}
  helix_point_m: [0.0, 0.0, 0.0]

# pbrt-bake's library: per-vertex values from vismaps, and the mesh formats it edits in place.
add_library(pbrt_bake STATIC
  bake_values.cpp json.cpp mesh_document.cpp ply_document.cpp obj_document.cpp gltf_document.cpp)
target_link_libraries(pbrt_bake PUBLIC pbrt_prt)
target_compile_options(pbrt_bake PRIVATE ${PBRT_WARNING_FLAGS})
set_target_properties(pbrt_bake PROPERTIES POSITION_INDEPENDENT_CODE ON)

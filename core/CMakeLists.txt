# pbd_core: data types and algorithms (no files, no GL, no printing).
# FCL and Embree are private: only core/collision.cc and core/ray_casting.cc include them, so no
# public header of the layer exposes a third-party geometry type (docs/building.md).
find_package(fcl REQUIRED)
find_package(embree 3 REQUIRED)

pbd_layer(pbd_core)
target_link_libraries(pbd_core PUBLIC Eigen3::Eigen PRIVATE fcl embree)

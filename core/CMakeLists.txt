# pbd_core: data types and algorithms (no files, no GL, no printing).
# FCL and Embree are private: only core/collision.cc, core/robot_collision.cc and core/ray_casting.cc
# include them, so no public header of the layer
# exposes a third-party geometry type (docs/building.md).
find_package(fcl REQUIRED)
find_package(embree 3 REQUIRED)
# NLopt (Nelder–Mead, Kang §7.8.1) and Qhull (wrench-space hulls, Ferrari–Canny ε) are private too:
# only the translator's .cc files include them.
find_package(NLopt REQUIRED)
find_package(Qhull REQUIRED)

pbd_layer(pbd_core)
target_link_libraries(pbd_core PUBLIC Eigen3::Eigen PRIVATE fcl embree NLopt::nlopt Qhull::qhull_r)

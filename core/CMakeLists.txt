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
if(PBD_FUZZ)
  # The core files the fuzz targets reach straight after parsing (tests/fuzz/): mesh validation and
  # surface sampling, range-image checks, the robot model's kinematics, and the contact web, VF
  # mapping, taxonomy and oppositions of `pbd grasp`'s contacts. They get libFuzzer's coverage
  # instrumentation; the rest of the layer does not (CMakeLists.txt, PBD_FUZZ_COVERAGE).
  set_source_files_properties(mesh.cc surface_sampling.cc range_image.cc robot_model.cc contact_web.cc
    virtual_finger.cc grasp_taxonomy.cc opposition_space.cc
    PROPERTIES COMPILE_OPTIONS "${PBD_FUZZ_COVERAGE}")
endif()

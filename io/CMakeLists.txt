pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
# OpenCV imgcodecs decodes / encodes range-image depth files (16-bit PNG, float TIFF) in
# io/range_image_io.cc and camera images in io/gray_image_io.cc (imgproc: colour to grey); private,
# so no OpenCV type reaches a header.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc)

# Robot descriptions: URDF through urdfdom (io/robot_urdf.cc), MJCF through tinyxml2
# (io/robot_mjcf.cc); private, so no parser type reaches a header.
find_package(urdfdom REQUIRED)
find_package(tinyxml2 REQUIRED)

pbd_layer(pbd_io)
target_link_libraries(pbd_io PUBLIC pbd_core PRIVATE nlohmann_json::nlohmann_json assimp::assimp PkgConfig::XXHASH
  opencv_core opencv_imgcodecs opencv_imgproc urdfdom::urdfdom_model tinyxml2::tinyxml2)
target_include_directories(pbd_io SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(pbd_io PRIVATE PBD_ASSET_DIR="${PBD_ASSET_DIR}" PBD_SHARED_DATA_DIR="${PBD_SHARED_DATA_DIR}")
if(PBD_FUZZ)
  target_compile_options(pbd_io PRIVATE ${PBD_FUZZ_COVERAGE})
endif()

# pbd_vision: camera rigs' images — calibration and multibaseline stereo depth (Kang §3.2,
# Appendix C). OpenCV (core, imgproc, features2d, calib3d) is private: no OpenCV type reaches a header of the layer.
find_package(OpenCV REQUIRED COMPONENTS core imgproc features2d calib3d)

pbd_layer(pbd_vision)
target_link_libraries(pbd_vision PUBLIC pbd_core PRIVATE opencv_core opencv_imgproc opencv_features2d opencv_calib3d)
target_include_directories(pbd_vision SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# pipeline/reconstruct: ArUco marker detection (OpenCV contrib's aruco, Debian libopencv-contrib-dev 4.6;
# marker_detect.cpp only) and cv::imread for the undistorted photos. Eigen (triangulation, plane fit) is
# already linked by pipeline/CMakeLists.txt.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs aruco)
target_link_libraries(vitrine_pipeline PRIVATE ${OpenCV_LIBS})
target_include_directories(vitrine_pipeline PRIVATE ${OpenCV_INCLUDE_DIRS})

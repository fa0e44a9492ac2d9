# SPDX-License-Identifier: MIT
add_executable(fsd-dataset main.cpp)
# Renders the CenterNet training/test data (tools/train/) and evaluates a model on the
# held-back test split through cv::dnn beside the classical colour detector.
target_link_libraries(fsd-dataset PRIVATE fsd::vision fsd_app_common)
fsd_warnings(fsd-dataset PRIVATE)
set_source_files_properties(main.cpp PROPERTIES COMPILE_OPTIONS "-O2")

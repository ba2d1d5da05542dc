# common: checks, conventions, message building and hashing shared by every part.
find_package(OpenSSL REQUIRED)
add_library(graspd_common STATIC sha256.cpp)
target_include_directories(graspd_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(graspd_common PRIVATE OpenSSL::Crypto graspd_warnings graspd_sanitizers)

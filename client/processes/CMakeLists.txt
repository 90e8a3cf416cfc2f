# Child processes started and stopped by their pid (POSIX only).
add_library(fv_processes local_processes.cpp)
target_include_directories(fv_processes PUBLIC ${PROJECT_SOURCE_DIR})

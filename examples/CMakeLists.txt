# Example programs the README runs.
add_subdirectory(cga_tour)

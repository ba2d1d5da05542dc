# Plugins: one folder per shared library (grasp styles, controllers).

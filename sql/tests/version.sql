SELECT motion_version();

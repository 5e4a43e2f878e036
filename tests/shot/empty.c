/* A library with none of the symbols the real one has: stands in for a
   machine without EGL or OSMesa in test_shot.py. */
int attitude_fake_gl_library;

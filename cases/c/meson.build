# The C example, built in-tree too so a broken example breaks the build.
drop2d_c = executable('drop2d', 'drop2d.c', dependencies: libsph_dep)

# The C example, built in-tree too so a broken example breaks the build.
drop2d_c = executable('drop2d', 'drop2d.c', dependencies: libsph_dep)
# Your own kernel and EOS through sph_plugin.h (run by the test c_user_tables).
user_tables_c = executable('user_tables', 'user_tables.c', dependencies: [libsph_dep, m_dep])

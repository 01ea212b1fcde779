# A rig file with nothing in it but comments.

# (spec_load must call it empty at 1:1)

rig: inc
model: !include no_such_file.yaml

rig: inc
model: !include include_part.yaml

# included by include_main.yaml
materials:
  - name: steel
    E: -5

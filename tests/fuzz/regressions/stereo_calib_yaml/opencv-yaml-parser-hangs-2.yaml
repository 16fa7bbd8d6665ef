%YAML:1.0
---s: 3
...
- D1: %!op 2
   dt: d: !!ope
...
D1: !rix  data: [ 
   rows: 3
...
- ' 
   cols: 5   dt%. ]

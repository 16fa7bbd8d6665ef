%YAML:1.`mtatrix
   rows:¦ 2
   cols: 3
   s: 0
 ö :--
units0 ,
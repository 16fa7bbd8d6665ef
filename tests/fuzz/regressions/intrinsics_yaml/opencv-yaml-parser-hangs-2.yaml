%YAML:1.0
---ÔKdata6[:  depth%YA!L -M:1.0
-pt-Ñ --!o-:
K! Ñ]≠=!o%pen
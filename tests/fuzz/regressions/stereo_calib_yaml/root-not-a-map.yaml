%YAML:1.0
-%
model M
  import = Modelica.Units.SI;
end M;

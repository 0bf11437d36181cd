model M
  import Modelica.Units.SI.*;
  Real x;
equation
  x = 1;
end M;

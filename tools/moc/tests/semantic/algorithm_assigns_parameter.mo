model M
  parameter Real k = 2;
  Real x;
algorithm
  x := time;
  k := 3;
end M;

model M
  parameter Integer n = -1;
  Real x[n];
  Real y = time;
end M;

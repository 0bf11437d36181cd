model M
  Real x;
  Real y;
equation
  x = time;
  y = x[1];
end M;

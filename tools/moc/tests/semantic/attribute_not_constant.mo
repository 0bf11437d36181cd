model M
  Real y = time;
  Real x(min = y);
equation
  x = 2;
end M;

model M
  Real x;
  Real y;
  Real z;
equation
  x + y = 1;
  x = 2 * time;
  x = 3 * time;
end M;

model M
  Real x;
  Real y;
equation
  x = time;
  y = 2 * time;
  (x > 1) = (y > 1);
end M;

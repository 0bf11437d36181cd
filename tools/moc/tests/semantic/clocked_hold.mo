model M
  Real x;
  Real y;
equation
  x = time;
  y = hold(x);
end M;

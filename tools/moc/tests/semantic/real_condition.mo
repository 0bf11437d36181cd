model M
  Real x;
  Real y;
equation
  x = time;
  y = if x then 1 else 2;
end M;

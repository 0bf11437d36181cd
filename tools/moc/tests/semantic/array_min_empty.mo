model M
  Real y;
equation
  y = min(fill(1.0, 0));
end M;

model M
  Real x = time;
  Real y = x > 0.5;
end M;

model M
  Real x = time;
  Real y = if not x then 1 else 0;
end M;

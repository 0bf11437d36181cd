model M
  Real x = time;
equation
  assert(x > 0, "x", level = 3);
end M;

model M
  Real x = time;
equation
  assert(x, "x is not zero");
end M;

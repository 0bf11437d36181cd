model M
  Real x = time;
equation
  assert(false, "never met");
end M;

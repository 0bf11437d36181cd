model M
  Boolean b;
  Real x;
equation
  x = time;
end M;

model M
  Real x;
equation
  x = pre(x);
end M;

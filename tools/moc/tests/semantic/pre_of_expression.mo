model M
  Integer n;
  Integer m;
equation
  n = 1;
  m = pre(n + 1);
end M;

record R
  input Real x;
end R;
model M
  R r(x = 1);
end M;

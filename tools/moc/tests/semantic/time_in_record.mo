record R
  Real x = time;
end R;
model M
  R r;
end M;

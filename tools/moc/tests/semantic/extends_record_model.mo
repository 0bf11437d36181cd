model A
  Real x = 1;
end A;
record R
  extends A;
end R;
model M
  R r;
end M;

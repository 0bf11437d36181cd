record R
  final parameter Integer i1 = 10;
  parameter Integer i2 = 20;
end R;
model M
  R r(i1 = 300);
end M;

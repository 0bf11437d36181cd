model M
  record R
    flow Real x = 1.0;
  end R;
  R r;
end M;

package P
  constant Real x = 1;
  model M
    Real x = 2;
    model Inner
      Real y = x;
    end Inner;
    Inner i;
  end M;
end P;
